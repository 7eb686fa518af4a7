this is not XML at all { "robot": 1 }
