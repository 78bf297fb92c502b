"""The tools the checks and the simulator run: finding them (``tools``), compiling the generated C and
its harnesses (``build``), C structs shared with ctypes from one table (``cstruct``) and loading the
compiled C with ctypes (``library``).  Below sim/ and verify/, so that neither reaches into the other
for its compiler."""
