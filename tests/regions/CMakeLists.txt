# tests of the regions layer
