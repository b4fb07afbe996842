# Bad robot file: a list (line 2) where a mapping belongs.
- name: list
- convention: standard
