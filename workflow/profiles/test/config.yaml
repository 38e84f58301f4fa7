# A tiny study for the tests (params/study_test.yaml): 2 x 2 cases, dp = 0.025, 0.3 s.
cores: 2
configfiles: [params/study.yaml, params/study_test.yaml]
