# pre-commit hook: `cubesat-res check` on every changed design (a YAML with `requirements:`); the commit
# is refused when one breaks its resonance margins (exit 1) or does not validate (exit 2).
# Set `files:` in your .pre-commit-config.yaml to where your designs are (default: designs/).
- id: cubesat-res-check
  name: resonance margins (cubesat-res check)
  entry: bash -c 'status=0; for f in "$@"; do cubesat-res check "$f" || code=$?; if [ "${code:-0}" -gt "$status" ]; then status=$code; fi; code=0; done; exit "$status"' --
  language: python
  files: ^designs/.*\.ya?ml$
