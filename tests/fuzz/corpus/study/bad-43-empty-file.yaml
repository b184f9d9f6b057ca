# expect: 1:1 the study file is empty
