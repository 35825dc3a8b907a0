; A problem file for `cip-tamp plan --problem examples/kitchen_problem.pddl` (or `cip-tamp run`).
; Only the domain and the goal: the objects and the initial state are grounded from the world.
(define (problem open-everything)
  (:domain kitchen)
  (:goal (and (open door1)
              (open drawer1))))
