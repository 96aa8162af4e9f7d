# models layer: filled in by its implementer
