# cip-tamp skill 'close_door' v1; written by save_skill -- hashes must match.
name: close_door
version: 1
object_type: door
pddl:
  parameters:
    o: door
  precondition:
  - (not (closed ?o))
  - (forall (?x - drawer) (not (obstructs ?x ?o)))
  add:
  - (closed ?o)
  delete:
  - (open ?o)
success:
  object: o
  joint:
    at_least: null
    at_most: 0.05
observation:
  dim: 21
  names:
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
  frame: part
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
    min_stiffness: 10.0
    frame: part
description: close_door learned with TD3 (cip_bc) on the 'kitchen_train_wide' domain
components:
  policy:
    kind: mlp
    hidden:
    - 256
    - 256
    activation: relu
    output: tanh
  environment:
    task: close_door
    domain: kitchen_train_wide
    part: door1
    control_hz: 20
    horizon: 100
    ablation: cip_bc
  initiation:
    kind: grasp_initiation_set
    candidates: handle frame, roll x tilt
  training:
    ablation: cip_bc
    episodes: 60
    seed: 0
    env_steps: 3222
    demonstrations: 40
    n_step: 10
    short_step: 5
    deployed_actor: averaged
    eval_success_rate: 1.0
    wall_time_s: 1089.17
files:
  policy:
    path: policy.safetensors
    sha256: 076eb6f0e44bfac392cb3e271d8d66071e1b328b5a9edfcd2a4de6d8bcc82490
    tensors:
      net.0.weight:
      - 256
      - 21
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
    sha256: 5f104d3cd7601c4d3e8d4d4d04bd60a9bc25504fd7caf006139f1e36909fc7cb
    tensors: {}
format: 1
