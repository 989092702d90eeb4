site_name: graspopt
site_description: Grasp planning and control for soft grippers (fluid fingertips, bent sheets, the STU hand)
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - tables
  - admonition
  - toc:
      permalink: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: null
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
hooks:
  - docs/hooks.py
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Models:
      - Fluid fingertip and fragile objects: models/fluid-fingertip.md
      - Bent sheet: models/sheet.md
      - STU hand: models/stu.md
      - STU design studies: models/stu-design.md
      - Contacts and the SOCP: models/contact-socp.md
  - Reproduction report: reproduction.md
  - Reference:
      - Command line: cli.md
      - Problem files: schema.md
      - API: api.md
      - Performance: performance.md
  - Contributing: CONTRIBUTING.md
