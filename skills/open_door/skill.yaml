# cip-tamp skill 'open_door' v1; written by save_skill -- hashes must match.
name: open_door
version: 1
object_type: door
pddl:
  parameters:
    o: door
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
description: open_door learned with TD3 (cip_bc) on the 'kitchen_train_wide' domain
components:
  policy:
    kind: mlp
    hidden:
    - 256
    - 256
    activation: relu
    output: tanh
  environment:
    task: open_door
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
    env_steps: 3835
    demonstrations: 40
    n_step: 10
    short_step: 5
    deployed_actor: averaged
    eval_success_rate: 0.8
    wall_time_s: 208.2
files:
  policy:
    path: policy.safetensors
    sha256: dc893b9f4e55ec62597dfee422a81a120d4c6d38792c335ddc34b8db7092712a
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
    sha256: a589e94d12c13d764bd487fe14e75055fd8cbee1f22b5c47daa82acfd682dbc1
    tensors: {}
format: 1
