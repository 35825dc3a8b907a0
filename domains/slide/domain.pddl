; slide: one articulated slide. Types and predicates only -- actions come from the registered skills.
; How each predicate is read off the world: predicates.yaml.
(define (domain slide)
  (:requirements :typing :negative-preconditions)
  (:types slide - articulated)
  (:predicates
    (open ?o - articulated)   ; joint near the far ("open") end of its travel
    (closed ?o - articulated)) ; joint near the start ("closed") end
)
