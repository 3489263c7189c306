# .github/workflows/resonance-margins.yml — gate every satellite design of the repository on its
# resonance margins. A design is a YAML with a `requirements:` section under designs/.
# Failures show as annotations at the requirement's line; the JUnit reports are kept as an artifact.
name: resonance-margins
on: [push, pull_request]
jobs:
  check:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"
      - name: install cubesat-res
        # not on PyPI: install from the git remote your runners reach, pinned to a tag or commit
        run: pip install "cubesat-res @ git+https://<host>/<path>/cubesat-res.git@<tag>"
      - name: check the designs
        run: |
          mkdir -p reports
          status=0
          for f in designs/*.yaml; do
            cubesat-res check "$f" --format github --junit-xml "reports/$(basename "$f" .yaml).xml" || code=$?
            if [ "${code:-0}" -gt "$status" ]; then status=$code; fi
            code=0
          done
          exit "$status"
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: resonance-margins
          path: reports/
