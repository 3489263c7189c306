site_name: cubesat-res
site_description: Resonance analysis, simulation, damping and reorientation of aerodynamically stabilised CubeSats in low orbit
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
hooks:
  - tools/mkdocs_hooks.py
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            heading_level: 2
            members_order: source
markdown_extensions:
  - tables
  - admonition
  - attr_list
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.arithmatex:
      generic: true
extra_javascript:
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
validation:
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorial: tutorial.md
  - Commands:
      - commands/index.md
      - critical: commands/critical.md
      - budget: commands/budget.md
      - check: commands/check.md
      - lifetime: commands/lifetime.md
      - monitor: commands/monitor.md
      - inspect: commands/inspect.md
      - schema: commands/schema.md
      - simulate: commands/simulate.md
      - planar: commands/planar.md
      - damp: commands/damp.md
      - reorient: commands/reorient.md
      - montecarlo: commands/montecarlo.md
      - atlas: commands/atlas.md
      - explore: commands/explore.md
  - Scenario files: scenario.md
  - Model: model.md
  - Validation: validation.md
  - Ensembles on Dask: dask.md
  - Ensembles at scale: ensembles-at-scale.md
  - Operations: operations.md
  - CI recipes: ci.md
  - Python API: api.md
  - A notebook session: notebook.md
  - Benchmarks: benchmarks.md
  - Architecture: architecture.md
