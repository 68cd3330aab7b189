"""What every layer speaks: records, diagnostics and exit statuses, concepts, test outcomes."""
