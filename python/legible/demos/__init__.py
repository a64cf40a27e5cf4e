"""Demo steps run by `legible demo` (make demo)."""
