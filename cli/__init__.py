"""tririse: symbolic derivation and C code generation for a three-rotor UAV."""
__version__ = "0.1.0"
