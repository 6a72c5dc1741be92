site_name: activitykg
site_description: Knowledge graphs of everyday human activities, from recordings of people and objects
repo_url: https://github.com/activitykg/activitykg
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Using it:
      - Recordings: recordings.md
      - ROS bags and motion capture: rosbag.md
      - Grounding: grounding.md
      - Knowledge graph: knowledge-graph.md
      - SOMA/DUL terms in the store: soma-dul.md
      - Interaction rules: rules.md
      - Abduction: abduction.md
      - Evaluation: evaluation.md
      - Querying: querying.md
      - OWL classification: classification.md
      - Qualitative reasoning: qualitative-reasoning.md
      - Publishing: publishing.md
      - Building on a cluster: cluster.md
      - Notebooks and pictures: notebooks.md
  - Ontology:
      - Ontology: ontology.md
      - Ontology patterns: ontology-patterns.md
  - Reference:
      - Command line: cli.md
      - Python API: api.md
      - Layout: layout.md
      - Reliability: reliability.md
  - Benchmarks:
      - Overview: benchmarks/index.md
      - Grounding: benchmarks/grounding.md
      - Knowledge graph: benchmarks/knowledge-graph.md
      - ROS bags: benchmarks/rosbag.md
      - Qualitative reasoning: benchmarks/qualitative.md
      - Cluster builds: benchmarks/cluster.md
  - Real datasets: datasets.md
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
  - mkdocs-click
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [build/typecheck]
          options:
            docstring_style: sphinx
            show_signature_annotations: true
            separate_signature: true
validation:
  nav:
    omitted_files: warn     # with --strict, a page left out of the navigation fails the build
