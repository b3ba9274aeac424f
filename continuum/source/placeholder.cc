namespace mesowall::continuum { void placeholder() {} }
