; Tower of Hanoi: disks stacked on pegs, one disk moved at a time, never
; onto a smaller disk.  Pegs and disks are both places a disk can rest on.
(define (domain hanoi)
  (:requirements :strips :typing)
  (:types
    disk peg - place
    place)
  (:predicates
    (on ?d - disk ?x - place)
    (clear ?x - place)
    (smaller ?x - place ?d - disk))

  ; Move the top disk ?d from ?from (a peg or the disk under it) onto ?to.
  ; ?to must be clear and larger than ?d; every peg counts as larger than
  ; every disk, so an empty peg always accepts a disk.
  (:action move
    :parameters (?d - disk ?from - place ?to - place)
    :precondition (and (on ?d ?from)
                       (clear ?d)
                       (clear ?to)
                       (smaller ?to ?d))
    :effect (and (on ?d ?to)
                 (clear ?from)
                 (not (on ?d ?from))
                 (not (clear ?to)))))
