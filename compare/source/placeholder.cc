namespace mesowall::compare { void placeholder() {} }
