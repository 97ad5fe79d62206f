# a malformed accuracy map (tests/bad-input): its entries are not mappings
entries: [1, 2]
