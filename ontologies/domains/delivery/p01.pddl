; Take the parcel from the mailroom to office 4, whose door is locked; the
; key hangs in reception.
(define (problem delivery-p01)
  (:domain delivery)
  (:objects
    courier - robot
    mailroom corridor reception office-4 - room
    mail-door reception-door office-door - door
    parcel1 - parcel
    office-key - key)
  (:init
    (robot-in courier corridor)
    (connects mail-door corridor mailroom) (connects mail-door mailroom corridor)
    (connects reception-door corridor reception) (connects reception-door reception corridor)
    (connects office-door corridor office-4) (connects office-door office-4 corridor)
    (unlocked mail-door)
    (unlocked reception-door)
    (locked office-door)
    (opens office-key office-door)
    (item-in parcel1 mailroom)
    (item-in office-key reception))
  (:goal (item-in parcel1 office-4)))
