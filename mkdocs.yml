site_name: mobile-pointer
site_description: >-
  Pan/tilt pointing control on a mobile robot with prescribed platform motion
  (a reproduction of Gomes & Ferreira), checked against Pinocchio.
docs_dir: docs
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_source: false

nav:
  - Home: index.md
  - Guides:
      - Robots: robots.md
      - Motion: motion.md
      - Robustness: robustness.md
      - Perception: perception.md
      - Stabilisation: stabilisation.md
      - Sweeps: sweeps.md
  - The paper:
      - Derivations: derivations.md
      - Errata: errata.md
  - API reference:
      - mobile_pointer: api/index.md
      - robot: api/robot.md
      - motion: api/motion.md
      - pointing: api/pointing.md
      - dynamics: api/dynamics.md
      - control: api/control.md
      - scenario: api/scenario.md
      - simulation: api/simulation.md
      - results: api/results.md
      - sweeps: api/sweeps.md
      - views: api/views.md
      - paper: api/paper.md
      - keys: api/keys.md
