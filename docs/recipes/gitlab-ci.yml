# .gitlab-ci.yml job — gate every satellite design (designs/*.yaml, each with `requirements:`) on its
# resonance margins; GitLab shows the JUnit reports in the merge request's test summary.
resonance-margins:
  image: python:3.12
  script:
    - pip install "cubesat-res @ git+https://<host>/<path>/cubesat-res.git@<tag>"  # not on PyPI: your remote, pinned
    - mkdir -p reports
    - status=0; for f in designs/*.yaml; do cubesat-res check "$f" --junit-xml "reports/$(basename "$f" .yaml).xml" || code=$?; if [ "${code:-0}" -gt "$status" ]; then status=$code; fi; code=0; done; exit "$status"
  artifacts:
    when: always
    reports:
      junit: reports/*.xml
