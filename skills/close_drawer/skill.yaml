# cip-tamp skill 'close_drawer' v1; written by save_skill -- hashes must match.
name: close_drawer
version: 1
object_type: drawer
pddl:
  parameters:
    o: drawer
    d: door
  precondition:
  - (not (closed ?o))
  - (forall (?b - door) (imply (blocks ?b ?o) (open ?b)))
  add:
  - (closed ?o)
  delete:
  - (open ?o)
  - (obstructs ?o ?d)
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
description: close_drawer learned with TD3 (cip_bc) on the 'kitchen_train_wide' domain
components:
  policy:
    kind: mlp
    hidden:
    - 256
    - 256
    activation: relu
    output: tanh
  environment:
    task: close_drawer
    domain: kitchen_train_wide
    part: drawer1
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
    env_steps: 1745
    demonstrations: 40
    n_step: 10
    short_step: 5
    deployed_actor: averaged
    eval_success_rate: 1.0
    wall_time_s: 499.71
files:
  policy:
    path: policy.safetensors
    sha256: 4d925dde765c8e1108b89ec42b15cd31748980673b12f2e15a3b67dbe81239f7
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
    sha256: 47c0f1f95885b0e509c8a054058e4d7e2c255c56d91ee314730222d1a24c3f39
    tensors: {}
format: 1
