# planning layer: filled in by its implementer
