"""Shared fixtures of the wbik Python tests: the bundled models and a small arm built in code."""

import math
import os
from pathlib import Path

import numpy as np
import pytest

import wbik

SOURCE_DIR = Path(os.environ.get("WBIK_SOURCE_DIR", Path(__file__).resolve().parents[2]))
MODELS_DIR = Path(os.environ.get("WBIK_MODELS_DIR", SOURCE_DIR / "models"))
ASIMO = MODELS_DIR / "asimo21.urdf"
# The real robots' URDFs beside the clone (tests skip when they are absent).
SHARED_URDF_DIR = Path(os.environ.get("WBIK_SHARED_URDF_DIR", SOURCE_DIR.parent / "shared" / "urdf"))

ARM_URDF = """<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper"><inertial><mass value="2"/><origin xyz="0 0 0.2"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><mass value="1"/><origin xyz="0 0 0.15"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="hand"><inertial><mass value="0.5"/><origin xyz="0 0 0.05"/>
    <inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="slider"/>
  <joint name="shoulder_yaw" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="3"/></joint>
  <joint name="shoulder_pitch" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0 0 0.4" rpy="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="2.5" effort="1" velocity="3"/></joint>
  <joint name="elbow" type="revolute"><parent link="fore"/><child link="hand"/>
    <origin xyz="0.05 0 0.3"/><axis xyz="1 0 1"/><limit lower="-2.5" upper="0.5" effort="1" velocity="3"/></joint>
  <joint name="wrist_slide" type="prismatic"><parent link="hand"/><child link="slider"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-0.05" upper="0.1" effort="1" velocity="0.5"/></joint>
</robot>
"""


@pytest.fixture(scope="session")
def asimo():
    return wbik.load_urdf(ASIMO)


@pytest.fixture(scope="session")
def arm():
    return wbik.load_urdf_string(ARM_URDF)


def central_difference(f, q, h=1e-6):
    """Columns d f / d q_i by central differences."""
    columns = []
    for i in range(q.size):
        dq = np.zeros_like(q)
        dq[i] = h
        columns.append((np.asarray(f(q + dq)) - np.asarray(f(q - dq))) / (2 * h))
    return np.stack(columns, axis=-1)


def rotation_log(R):
    """The rotation vector of R (angle < pi)."""
    angle = math.acos(max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0)))
    if angle < 1e-12:
        return np.zeros(3)
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return angle / (2.0 * math.sin(angle)) * w
