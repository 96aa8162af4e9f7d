# supervisor layer: filled in by its implementer
