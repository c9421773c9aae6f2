site_name: dexgroup
site_description: Gross-motion analysis of robot hands over Hervé's group of rigid-body displacements
docs_dir: docs
strict: true
exclude_docs: |
  /hooks/
hooks:
  - docs/hooks/reference.py
  - docs/hooks/lattice.py
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
      toc_depth: 3
  - pymdownx.superfences
  - mkdocs-click
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            heading_level: 2
            members_order: source
            merge_init_into_class: true
# The pages, in reading order. A new page goes into the section it belongs to.
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - User guide:
      - The .hand language: hand-language.md
      - Importing URDF and MJCF: models.md
      - Reading an analysis: results.md
      - Actuation schemes: schemes.md
      - Designing hands: design.md
      - Pictures: pictures.md
      - The rule language: rules.md
  - Reference:
      - Command line: reference/cli.md
      - Python API: reference/api.md
      - Shipped rules: reference/rules.md
      - The subgroup lattice: reference/lattice.md
      - JSON output: reference/json.md
  - Background:
      - Mathematics: mathematics.md
      - The subgroup lattice: lattice.md
      - The certificate: certificate.md
      - Where the paper is wrong: paper.md
      - Architecture: architecture.md
      - Performance: performance.md
validation:
  links:
    anchors: warn
