; A sorting robot takes loose pieces from pick-up spots (a conveyor, a
; tray, a pile) and drops each one into a bin whose label matches the
; piece: either its colour or the material it is made of.  The goal says
; only that a piece is sorted; the bin labels decide where it may go.
(define (domain sorting)
  (:requirements :strips :typing)
  (:types
    robot
    piece
    bin
    spot
    colour
    material)
  (:constants
    red green blue yellow - colour
    plastic paper metal glass - material)
  (:predicates
    (piece-at ?p - piece ?s - spot)
    (gripping ?r - robot ?p - piece)
    (gripper-empty ?r - robot)
    (has-colour ?p - piece ?c - colour)
    (made-of ?p - piece ?m - material)
    (bin-for-colour ?b - bin ?c - colour)
    (bin-for-material ?b - bin ?m - material)
    (in-bin ?p - piece ?b - bin)
    (sorted-by-colour ?p - piece)
    (sorted-by-material ?p - piece))

  (:action grab
    :parameters (?r - robot ?p - piece ?s - spot)
    :precondition (and (piece-at ?p ?s) (gripper-empty ?r))
    :effect (and (gripping ?r ?p)
                 (not (piece-at ?p ?s))
                 (not (gripper-empty ?r))))

  (:action set-down
    :parameters (?r - robot ?p - piece ?s - spot)
    :precondition (gripping ?r ?p)
    :effect (and (piece-at ?p ?s)
                 (gripper-empty ?r)
                 (not (gripping ?r ?p))))

  (:action drop-by-colour
    :parameters (?r - robot ?p - piece ?b - bin ?c - colour)
    :precondition (and (gripping ?r ?p) (has-colour ?p ?c) (bin-for-colour ?b ?c))
    :effect (and (in-bin ?p ?b)
                 (sorted-by-colour ?p)
                 (gripper-empty ?r)
                 (not (gripping ?r ?p))))

  (:action drop-by-material
    :parameters (?r - robot ?p - piece ?b - bin ?m - material)
    :precondition (and (gripping ?r ?p) (made-of ?p ?m) (bin-for-material ?b ?m))
    :effect (and (in-bin ?p ?b)
                 (sorted-by-material ?p)
                 (gripper-empty ?r)
                 (not (gripping ?r ?p)))))
