# regions layer: filled in by its implementer
