; Kitchen: a cabinet whose hinged door blocks the drawer behind it.
; Types and predicates only -- the actions are compiled from the registered skills' skill.yaml.
; How each predicate is read off the world: predicates.yaml.
(define (domain kitchen)
  (:requirements :typing :negative-preconditions :universal-preconditions :disjunctive-preconditions)
  (:types door drawer - articulated)
  (:predicates
    (open ?o - articulated)              ; joint near the open end of its travel
    (closed ?o - articulated)            ; joint near the closed end
    (ajar ?o - articulated)              ; joint between 0.2 and 0.6 of its travel
    (blocks ?d - door ?o - articulated)  ; static: closed ?d keeps ?o from moving
    (obstructs ?o - drawer ?d - door))   ; from the state: ?o sticks out so far that ?d cannot close
)
