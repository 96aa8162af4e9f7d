# control layer: filled in by its implementer
