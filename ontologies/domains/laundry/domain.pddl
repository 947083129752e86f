; A laundry robot moves garments one at a time between laundry spots (a
; hamper, a folding table, a shelf) and the machines.  Running the washing
; machine washes every garment inside it, leaving it clean but wet;
; running the dryer dries every wet garment inside it.  A clean, dry
; garment lying on the folding table can be folded.
(define (domain laundry)
  (:requirements :strips :typing :conditional-effects)
  (:types
    shirt trousers sock towel - garment
    washing-machine dryer - appliance
    hamper folding-table linen-shelf - laundry-spot
    robot garment appliance laundry-spot)
  (:predicates
    (at-spot ?g - garment ?s - laundry-spot)
    (in-appliance ?g - garment ?a - appliance)
    (holding ?r - robot ?g - garment)
    (hands-free ?r - robot)
    (dirty ?g - garment)
    (clean ?g - garment)
    (wet ?g - garment)
    (dry ?g - garment)
    (folded ?g - garment))

  (:action pick-up
    :parameters (?r - robot ?g - garment ?s - laundry-spot)
    :precondition (and (at-spot ?g ?s) (hands-free ?r))
    :effect (and (holding ?r ?g)
                 (not (at-spot ?g ?s))
                 (not (hands-free ?r))))

  (:action lay-down
    :parameters (?r - robot ?g - garment ?s - laundry-spot)
    :precondition (holding ?r ?g)
    :effect (and (at-spot ?g ?s)
                 (hands-free ?r)
                 (not (holding ?r ?g))))

  (:action load
    :parameters (?r - robot ?g - garment ?a - appliance)
    :precondition (holding ?r ?g)
    :effect (and (in-appliance ?g ?a)
                 (hands-free ?r)
                 (not (holding ?r ?g))))

  (:action unload
    :parameters (?r - robot ?g - garment ?a - appliance)
    :precondition (and (in-appliance ?g ?a) (hands-free ?r))
    :effect (and (holding ?r ?g)
                 (not (in-appliance ?g ?a))
                 (not (hands-free ?r))))

  (:action run-washer
    :parameters (?w - washing-machine)
    :precondition (and)
    :effect (forall (?g - garment)
              (when (in-appliance ?g ?w)
                (and (clean ?g)
                     (wet ?g)
                     (not (dirty ?g))
                     (not (dry ?g))
                     (not (folded ?g))))))

  (:action run-dryer
    :parameters (?d - dryer)
    :precondition (and)
    :effect (forall (?g - garment)
              (when (and (in-appliance ?g ?d) (wet ?g))
                (and (dry ?g)
                     (not (wet ?g))))))

  (:action fold
    :parameters (?r - robot ?g - garment ?t - folding-table)
    :precondition (and (at-spot ?g ?t) (clean ?g) (dry ?g) (hands-free ?r))
    :effect (folded ?g)))
