"""Scenario timelines for `strip-line run`: the parser lives in the ROS-free core
(strip_model.scenario), where `strip-bag analyze` reads the same files."""

from strip_model.scenario import (  # noqa: F401
    EVENT_KEYS, KGF_TO_N, READING_PARAMETER, TARGET_ALIASES, TENSION_RANGE_N, ParameterAction,
    Scenario, ScenarioError, TensionSegment, load_scenario, parse_scenario)
