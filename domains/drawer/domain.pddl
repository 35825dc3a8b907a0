; drawer: one articulated drawer. Types and predicates only -- actions come from the registered skills.
; How each predicate is read off the world: predicates.yaml.
(define (domain drawer)
  (:requirements :typing :negative-preconditions)
  (:types drawer - articulated)
  (:predicates
    (open ?o - articulated)   ; joint near the far ("open") end of its travel
    (closed ?o - articulated)) ; joint near the start ("closed") end
)
