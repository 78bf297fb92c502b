# A downstream firmware repository's CI job (GitHub Actions syntax): the committed generated C must be what
# tririse generates from the committed vehicle parameters, and must agree with tririse's numpy reference.
# cli/test_wheel.py runs its tririse steps against an installed wheel, so this file stays true.
name: generated C
on: [push, pull_request]
jobs:
  tririse:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: install tririse
        run: pip install "tririse==0.1.0"
      - name: generated C is up to date
        run: tririse check --params params/vehicle.toml --generated firmware/tricopter --json check.json
      - name: generated C agrees with the reference
        run: tririse verify --params params/vehicle.toml --generated firmware/tricopter -n 2000 --json verify.json
