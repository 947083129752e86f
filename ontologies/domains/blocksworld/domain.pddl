; Blocks on a table, moved one at a time by a robot gripper.
(define (domain blocksworld)
  (:requirements :strips :typing)
  (:types
    robot
    block)
  (:predicates
    (on ?x - block ?y - block)
    (ontable ?x - block)
    (clear ?x - block)
    (holding ?r - robot ?x - block)
    (handempty ?r - robot))

  (:action pick-up
    :parameters (?r - robot ?x - block)
    :precondition (and (clear ?x) (ontable ?x) (handempty ?r))
    :effect (and (holding ?r ?x)
                 (not (ontable ?x))
                 (not (clear ?x))
                 (not (handempty ?r))))

  (:action put-down
    :parameters (?r - robot ?x - block)
    :precondition (holding ?r ?x)
    :effect (and (ontable ?x)
                 (clear ?x)
                 (handempty ?r)
                 (not (holding ?r ?x))))

  (:action stack
    :parameters (?r - robot ?x - block ?y - block)
    :precondition (and (holding ?r ?x) (clear ?y))
    :effect (and (on ?x ?y)
                 (clear ?x)
                 (handempty ?r)
                 (not (holding ?r ?x))
                 (not (clear ?y))))

  (:action unstack
    :parameters (?r - robot ?x - block ?y - block)
    :precondition (and (on ?x ?y) (clear ?x) (handempty ?r))
    :effect (and (holding ?r ?x)
                 (clear ?y)
                 (not (on ?x ?y))
                 (not (clear ?x))
                 (not (handempty ?r)))))
