# Software of every rule, for `snakemake --use-conda`; the same pins as environment.txt
# (the documented route is the venv: python3.11 -m venv .venv && pip install -r environment.txt).
# railride itself is not installed here: the workflow's scripts put this checkout's src/ first
# on the path (workflow/scripts/_common.py), the library whose sources the rules track.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - numpy==2.4.6
      - scipy==1.17.1
      - pandas==3.1.2
      - matplotlib==3.11.2
      - jsonschema==4.26.0
      - markdown==3.11.3
      - pyyaml==6.0.5
