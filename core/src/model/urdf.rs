//! URDF -> Model (filled in by the URDF work item).
