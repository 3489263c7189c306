"""Pure physics: functions of arrays, SI units and radians, no I/O, no pydantic."""
