# tests of the planning layer
