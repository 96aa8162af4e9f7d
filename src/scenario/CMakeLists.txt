# scenario layer: filled in by its implementer
