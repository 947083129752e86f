; A robot packs loose items from the packing table into boxes.  A box takes
; items only while it is open and only up to its weight limit; fragile
; items need a box lined with padding first.  Finished boxes are sealed
; shut with tape.  Weights are in kilograms.
(define (domain packing)
  (:requirements :typing :numeric-fluents)
  (:types
    item
    box)
  (:predicates
    (loose ?i - item)
    (packed ?i - item ?b - box)
    (stowed ?i - item)
    (fragile ?i - item)
    (sturdy ?i - item)
    (box-open ?b - box)
    (padded ?b - box)
    (sealed ?b - box))
  (:functions
    (weight ?i - item)
    (load ?b - box)
    (max-load ?b - box))

  (:action pack
    :parameters (?i - item ?b - box)
    :precondition (and (loose ?i) (sturdy ?i) (box-open ?b)
                       (<= (+ (load ?b) (weight ?i)) (max-load ?b)))
    :effect (and (packed ?i ?b)
                 (stowed ?i)
                 (not (loose ?i))
                 (increase (load ?b) (weight ?i))))

  (:action pack-fragile
    :parameters (?i - item ?b - box)
    :precondition (and (loose ?i) (fragile ?i) (box-open ?b) (padded ?b)
                       (<= (+ (load ?b) (weight ?i)) (max-load ?b)))
    :effect (and (packed ?i ?b)
                 (stowed ?i)
                 (not (loose ?i))
                 (increase (load ?b) (weight ?i))))

  (:action unpack
    :parameters (?i - item ?b - box)
    :precondition (and (packed ?i ?b) (box-open ?b))
    :effect (and (loose ?i)
                 (not (packed ?i ?b))
                 (not (stowed ?i))
                 (decrease (load ?b) (weight ?i))))

  (:action add-padding
    :parameters (?b - box)
    :precondition (box-open ?b)
    :effect (padded ?b))

  (:action seal
    :parameters (?b - box)
    :precondition (box-open ?b)
    :effect (and (sealed ?b)
                 (not (box-open ?b)))))
