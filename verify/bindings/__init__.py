"""ctypes bindings of the compiled generated C."""
