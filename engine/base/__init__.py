"""Values every layer speaks: records, diagnostics, concepts."""
