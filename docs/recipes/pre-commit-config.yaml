# .pre-commit-config.yaml — refuse a commit whose changed designs (designs/*.yaml, each with
# `requirements:`) break their resonance margins; runs the cubesat-res installed in your environment.
# The repository also ships .pre-commit-hooks.yaml with the same hook: instead of `repo: local`,
#   - repo: https://<host>/<path>/cubesat-res.git   # the remote you reach
#     rev: <tag>
#     hooks: [{id: cubesat-res-check}]
# installs cubesat-res into pre-commit's own environment.
repos:
  - repo: local
    hooks:
      - id: cubesat-res-check
        name: resonance margins (cubesat-res check)
        entry: bash -c 'status=0; for f in "$@"; do cubesat-res check "$f" || code=$?; if [ "${code:-0}" -gt "$status" ]; then status=$code; fi; code=0; done; exit "$status"' --
        language: system
        files: ^designs/.*\.ya?ml$
