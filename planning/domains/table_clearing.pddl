; Table clearing by grasping and pushing: the domain of the thesis' final system (action-cost mode),
; written lifted (docs/facts/thesis-implementation.md §1.2) with two harmless additions: an object that
; has been removed can be neither grasped nor pushed again ((not (removed ?o)) preconditions).
;
; (on ?o1 ?o2)              o1 stands on o2
; (block_grasp ?o1 ?o2)     o1 prevents grasping o2
; (block_dir ?o1 ?o2 ?d)    o1 blocks pushing o2 along d
; (removed ?o)              o was grasped and dropped into the bin
; (ik_unfeasible_grasp ?o), (ik_unfeasible_dir ?o ?d): set by the IK backtracking (thesis Algorithm 1);
;                           every action deletes them for all objects, so they only forbid the first action.
; A push isolates the object: afterwards it blocks nobody and nobody blocks it (thesis §3.3).
; Costs: a grasp costs 1, a push (push-cost ?o ?d) from the problem (the risk of touching a neighbour).
(define (domain table_clearing)
  (:requirements :strips :typing :negative-preconditions :existential-preconditions
                 :universal-preconditions :conditional-effects :action-costs)
  (:types obj direction)
  (:predicates (on ?o1 - obj ?o2 - obj)
               (block_grasp ?o1 - obj ?o2 - obj)
               (block_dir ?o1 - obj ?o2 - obj ?d - direction)
               (removed ?o - obj)
               (ik_unfeasible_grasp ?o - obj)
               (ik_unfeasible_dir ?o - obj ?d - direction))
  (:functions (total-cost) - number
              (push-cost ?o - obj ?d - direction) - number)

  (:action grasp
    :parameters (?o - obj)
    :precondition (and (not (removed ?o))
                       (not (exists (?x - obj) (on ?x ?o)))
                       (not (exists (?x - obj) (block_grasp ?x ?o)))
                       (not (ik_unfeasible_grasp ?o)))
    :effect (and (removed ?o)
                 (forall (?x - obj) (when (on ?o ?x) (not (on ?o ?x))))
                 (forall (?x - obj) (when (block_grasp ?o ?x) (not (block_grasp ?o ?x))))
                 (forall (?x - obj ?d - direction) (when (block_dir ?o ?x ?d) (not (block_dir ?o ?x ?d))))
                 (forall (?x - obj ?d - direction) (not (ik_unfeasible_dir ?x ?d)))
                 (forall (?x - obj) (not (ik_unfeasible_grasp ?x)))
                 (increase (total-cost) 1)))

  (:action push
    :parameters (?o - obj ?dir - direction)
    :precondition (and (not (removed ?o))
                       (not (exists (?x - obj) (block_dir ?x ?o ?dir)))
                       (not (exists (?x - obj) (on ?x ?o)))
                       (not (exists (?x - obj) (on ?o ?x)))
                       (not (ik_unfeasible_dir ?o ?dir)))
    :effect (and (forall (?x - obj ?d - direction) (and (not (block_dir ?o ?x ?d)) (not (block_dir ?x ?o ?d))))
                 (forall (?x - obj) (and (not (block_grasp ?o ?x)) (not (block_grasp ?x ?o))))
                 (forall (?x - obj ?d - direction) (not (ik_unfeasible_dir ?x ?d)))
                 (forall (?x - obj) (not (ik_unfeasible_grasp ?x)))
                 (increase (total-cost) (push-cost ?o ?dir)))))
