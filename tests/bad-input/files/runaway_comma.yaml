- a
, b
