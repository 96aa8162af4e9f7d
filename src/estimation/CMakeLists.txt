# estimation layer: filled in by its implementer
