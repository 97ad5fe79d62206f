study: [bad
