# cip-tamp skill 'pull_lever' v1; written by save_skill -- hashes must match.
name: pull_lever
version: 1
object_type: lever
pddl:
  parameters:
    o: lever
  precondition:
  - (not (open ?o))
  add:
  - (open ?o)
  delete:
  - (closed ?o)
success:
  object: o
  joint:
    at_least: 0.8
    at_most: null
observation:
  dim: 35
  names:
  - q0
  - q1
  - q2
  - q3
  - q4
  - q5
  - q6
  - dq0
  - dq1
  - dq2
  - dq3
  - dq4
  - dq5
  - dq6
  - tcp_x
  - tcp_y
  - tcp_z
  - tcp_r00
  - tcp_r10
  - tcp_r20
  - tcp_r01
  - tcp_r11
  - tcp_r21
  - gripper_width
  - taxel_l0
  - taxel_l1
  - taxel_l2
  - taxel_r0
  - taxel_r1
  - taxel_r2
  - part_fraction
  - part_velocity
  - handle_dx
  - handle_dy
  - handle_dz
action:
  dim: 13
  names:
  - dx
  - dy
  - dz
  - rx
  - ry
  - rz
  - kpx
  - kpy
  - kpz
  - krx
  - kry
  - krz
  - gripper
  config:
    max_translation: 0.025
    max_rotation: 0.25
    max_stiffness: 300.0
    min_stiffness: 0.0
    frame: world
description: pull_lever learned with TD3 (cip_bc) on the 'lever' domain
components:
  policy:
    kind: mlp
    hidden:
    - 256
    - 256
    activation: relu
    output: tanh
  environment:
    task: lever
    domain: lever
    part: lever1
    control_hz: 20
    horizon: 100
    ablation: cip_bc
  initiation:
    kind: grasp_initiation_set
    candidates: handle frame, roll x tilt
  training:
    ablation: cip_bc
    episodes: 50
    seed: 0
    env_steps: 871
    demonstrations: 10
    eval_success_rate: 1.0
    wall_time_s: 68.53
files:
  policy:
    path: policy.safetensors
    sha256: 8490478b410e0f2c56ecc7ae5df48fc4a1b4a51b4fd6900a1eb87f1a63c1673b
    tensors:
      net.0.weight:
      - 256
      - 35
      net.0.bias:
      - 256
      net.2.weight:
      - 256
      - 256
      net.2.bias:
      - 256
      net.4.weight:
      - 13
      - 256
      net.4.bias:
      - 13
  initiation:
    path: initiation.json
    sha256: 5429fbbc35e11b53aada0e8016bb716f01e9908e694fe3e99340be77633586a8
    tensors: {}
format: 1
