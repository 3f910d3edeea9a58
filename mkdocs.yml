site_name: quadrotor-cosim
site_description: FMI co-simulation of the quadrotor control system of "Control of Quadrotor UAVs with Saturation and Time Delay", with a delay-aware master, campaigns and a CLI
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
    - search.highlight
markdown_extensions:
  - admonition
  - attr_list
  - def_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.details
  - pymdownx.snippets:
      base_path: [docs/snippets]
      check_paths: true
validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
exclude_docs: |
  gen_reference.py
  snippets/
nav:
  - Home: index.md
  - Tutorial:
      - First flight: tutorial/first-flight.md
  - How-to:
      - A lossy Vicon link: how-to/lossy-vicon-link.md
      - A slow Vicon link: how-to/slow-vicon-link.md
      - A wind gust: how-to/wind-gust.md
      - A sensor fault: how-to/sensor-fault.md
      - A delay-margin campaign: how-to/delay-margin-campaign.md
      - A Monte-Carlo campaign: how-to/monte-carlo-campaign.md
      - Export to libcosim: how-to/export-libcosim.md
      - A remote component: how-to/remote-component.md
      - PX4 in the loop: how-to/px4-in-the-loop.md
      - Scenario variants: how-to/scenario-variants.md
  - Explanation:
      - How the master steps: explanation/stepping.md
      - "FMI 2.0 and 3.0: what is supported": explanation/fmi-support.md
      - The Python components as FMI 3.0 FMUs: explanation/fmi3-python.md
      - Communication channels: explanation/channels.md
      - Scenario events: explanation/events.md
      - Stability criteria of campaigns: explanation/stability-criteria.md
      - Thesis notes and errata: explanation/thesis-notes.md
      - Reproducibility: explanation/reproducibility.md
      - Architecture: explanation/architecture.md
  - Reference:
      - Command line: reference/cli.md
      - Scenario schema: reference/scenario-schema.md
      - Campaign schema: reference/campaign-schema.md
      - FMUs: reference/fmus.md
      - Wire formats: reference/wire-formats.md
      - Python API: reference/python-api.md
  - Benchmarks: benchmarks.md
