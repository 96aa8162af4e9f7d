# tests of the scenario layer
