int layerViolationProbe() { return 0; }
