"""Exchange formats: :mod:`.ssp_import` reads an SSP 1.0 or 2.0 archive into a scenario mapping,
:mod:`.ssp_export` writes a resolved system as an SSP archive or an OSP system structure (for libcosim and other
hosts); :mod:`.ssp2` is what SSP 2.0 adds for FMI 3.0 components, on both sides."""
