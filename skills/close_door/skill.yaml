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
    min_stiffness: 10.0
    frame: tcp
description: close_door learned with TD3 (cip_bc) on the 'kitchen' domain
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
    domain: kitchen
    part: door1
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
    env_steps: 2677
    demonstrations: 10
    n_step: 10
    short_step: 5
    deployed_actor: averaged
    eval_success_rate: 1.0
    wall_time_s: 375.88
files:
  policy:
    path: policy.safetensors
    sha256: f66c0b891494fef08d45c528bfef3517d7c6b5759d61cb00ddf28b63ed048b9b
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
    sha256: 3e004bc1bd50ca59e640e0e4aff6838ec527246980ee6722db06b8696b13fccd
    tensors: {}
format: 1
