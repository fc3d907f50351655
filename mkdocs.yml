# The documentation site (issue #17): `bash scripts/docs.sh` builds and serves it,
# `mkdocs build --strict` is a step of scripts/check.sh. The references (CLI, experiment and
# campaign files, Python API) and the study's figures are generated when the site is built, by
# the hooks in scripts/docsite/ (robustarm runs; nothing is pasted).
site_name: robustarm
site_description: Trajectory-tracking control of robot manipulators whose dynamic model is wrong
docs_dir: docs
site_dir: site
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight

hooks:
  - scripts/docsite/hooks.py

# Notebooks are run by pytest (nbmake), not rendered by the site; their folder is listed on the
# notebooks page.
exclude_docs: |
  notebooks/
  *.py

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.inlinehilite

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            extensions:
              - scripts/docsite/griffe_roles.py:ReSTRoles
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            heading_level: 3
            members_order: source
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]
            # The seed's docstrings use "name : text" prose rather than numpy sections.
            docstring_options:
              warn_unknown_params: false

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - A tour: tour.md
  - The study:
      - study/index.md
      - "Chapter 2: models": study/models.md
      - "§3.1: computed torque": study/computed-torque.md
      - "§3.2: the robust law and its online ρ": study/robust.md
      - "§3.2: the boundary layer": study/boundary-layer.md
      - "§3.3: PD+ and the bounds": study/pd-plus.md
      - "Chapter 4: the SCARA": study/scara.md
      - "robustarm derive two_link": study/derive.md
      - The reproduction's numbers: reproduction.md
      - PD+ payload sweep: pd_plus.md
      - Choices where the seed is silent: choices.md
  - How-to guides:
      - A URDF robot: howto/urdf.md
      - MuJoCo as the plant: howto/mujoco.md
      - "A real arm end to end: the Gen3": howto/gen3.md
      - A wrong model: howto/wrong-model.md
      - Real-arm conditions: conditions.md
      - A campaign on a Dask cluster: howto/dask.md
      - Comparing controllers: howto/compare.md
      - The ρ-law options: rho_laws.md
      - Rigid-body trees and the SCARA: trees.md
      - Identification: identification.md
      - Tuning a controller: tuning.md
      - A league of controllers: league.md
      - Exporting a controller: export.md
      - The compiled engine: engine.md
      - Notebooks: notebooks.md
  - Reference:
      - Command line: reference/cli.md
      - Experiment file: reference/experiment-file.md
      - Campaign file: reference/campaign-file.md
      - Python API: reference/api/index.md
  - Design: design.md
  - Design guide: design-guide.md
  - Reliability: reliability.md
  - Measured figures: figures.md
