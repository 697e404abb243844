# expect: the spec must be a mapping
- just
- a list
