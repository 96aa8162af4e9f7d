# sim layer: filled in by its implementer
