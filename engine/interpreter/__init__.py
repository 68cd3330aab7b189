"""The safe-subset interpreter of decks, the pipeline (check, run), the check against the mesh."""
