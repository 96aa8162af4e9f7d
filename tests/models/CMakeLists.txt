# tests of the models layer
