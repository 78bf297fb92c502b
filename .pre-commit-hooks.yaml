# pre-commit hook of tririse: fails the commit when a folder of generated C is not what tririse generates from
# the committed parameters (README.md, "Using tririse in a firmware repository's CI").  Users set args to
# their own files.
- id: tririse-check
  name: tririse check (generated C up to date with its parameters)
  entry: tririse check
  language: python
  pass_filenames: false
  files: \.(toml|c|h|txt|md|json)$
  args: [--params, params/vehicle.toml, --generated, generated]
