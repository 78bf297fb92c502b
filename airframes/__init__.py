"""The airframes, one folder each: an airframe's tables (its structs' fields, defaults, ranges, relations,
codes and limits), its allocation's entries, its geometry, its vehicle parameter files and the hand-written C
fragments its template includes.  A second airframe is a sibling folder.  Plain data: an airframe imports
core alone (the layers of pyproject.toml's [tool.importlinter]).
"""
