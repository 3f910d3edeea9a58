"""Exchange formats: :mod:`.ssp_import` reads an SSP 1.0 archive into a scenario mapping, :mod:`.ssp_export`
writes a resolved system as an SSP archive or an OSP system structure (for libcosim and other hosts)."""
