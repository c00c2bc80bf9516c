; Listing 3.1 of the thesis (grounded domain, section 3.4.4), reconstructed from the OCR text
; and grounded for the five objects o0 ... o4 of Listing 3.2: one grasp action per object
; (cost 1) and one push action per object and direction (cost 2 each, in place of the
; listing's example 75). Test data for applyGroundedDomain.
(define (domain domain_table_clearing)
  (:requirements :adl :existential-preconditions :universal-preconditions
      :action-costs)
  (:types obj direction)
  (:predicates
    (block_push ?o1 - obj ?o2 - obj ?d - direction)
    (on ?o1 - obj ?o2 - obj)
    (block_grasp ?o1 - obj ?o2 - obj)
    (removed ?o - obj)
    (ik_unfeasible_dir ?o - obj ?d - direction)
    (ik_unfeasible_grasp ?o - obj)
  )
  (:functions (total-cost) - number)
  (:action grasp-o0
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(on ?x o0)))
      (not (exists (?x - obj)(block_grasp ?x o0)))
      (not (ik_unfeasible_grasp o0))
    )
    :effect
    (and
      (removed o0)
      (forall (?x - obj)
        (when (on o0 ?x) (not (on o0 ?x)))
      )
      (forall (?x - obj)
        (when (block_grasp o0 ?x) (not (block_grasp o0 ?x)))
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (block_push o0 ?x ?d)(not (block_push o0 ?x ?d)))
          )
        )
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
          )
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 1)
    )
  )
  (:action grasp-o1
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(on ?x o1)))
      (not (exists (?x - obj)(block_grasp ?x o1)))
      (not (ik_unfeasible_grasp o1))
    )
    :effect
    (and
      (removed o1)
      (forall (?x - obj)
        (when (on o1 ?x) (not (on o1 ?x)))
      )
      (forall (?x - obj)
        (when (block_grasp o1 ?x) (not (block_grasp o1 ?x)))
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (block_push o1 ?x ?d)(not (block_push o1 ?x ?d)))
          )
        )
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
          )
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 1)
    )
  )
  (:action grasp-o2
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(on ?x o2)))
      (not (exists (?x - obj)(block_grasp ?x o2)))
      (not (ik_unfeasible_grasp o2))
    )
    :effect
    (and
      (removed o2)
      (forall (?x - obj)
        (when (on o2 ?x) (not (on o2 ?x)))
      )
      (forall (?x - obj)
        (when (block_grasp o2 ?x) (not (block_grasp o2 ?x)))
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (block_push o2 ?x ?d)(not (block_push o2 ?x ?d)))
          )
        )
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
          )
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 1)
    )
  )
  (:action grasp-o3
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(on ?x o3)))
      (not (exists (?x - obj)(block_grasp ?x o3)))
      (not (ik_unfeasible_grasp o3))
    )
    :effect
    (and
      (removed o3)
      (forall (?x - obj)
        (when (on o3 ?x) (not (on o3 ?x)))
      )
      (forall (?x - obj)
        (when (block_grasp o3 ?x) (not (block_grasp o3 ?x)))
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (block_push o3 ?x ?d)(not (block_push o3 ?x ?d)))
          )
        )
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
          )
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 1)
    )
  )
  (:action grasp-o4
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(on ?x o4)))
      (not (exists (?x - obj)(block_grasp ?x o4)))
      (not (ik_unfeasible_grasp o4))
    )
    :effect
    (and
      (removed o4)
      (forall (?x - obj)
        (when (on o4 ?x) (not (on o4 ?x)))
      )
      (forall (?x - obj)
        (when (block_grasp o4 ?x) (not (block_grasp o4 ?x)))
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (block_push o4 ?x ?d)(not (block_push o4 ?x ?d)))
          )
        )
      )
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
          )
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 1)
    )
  )
  (:action push-o0-dir1
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o0 dir1)))
      (not (exists (?x - obj)(on ?x o0)))
      (not (exists (?x - obj)(on o0 ?x)))
      (not (ik_unfeasible_dir o0 dir1))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o0 ?x ?d) (not (block_push o0 ?x ?d)))
              (when (block_push ?x o0 ?d) (not (block_push ?x o0 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o0 ?x) (not (block_grasp o0 ?x)))
          (when (block_grasp ?x o0) (not (block_grasp ?x o0)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o0-dir2
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o0 dir2)))
      (not (exists (?x - obj)(on ?x o0)))
      (not (exists (?x - obj)(on o0 ?x)))
      (not (ik_unfeasible_dir o0 dir2))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o0 ?x ?d) (not (block_push o0 ?x ?d)))
              (when (block_push ?x o0 ?d) (not (block_push ?x o0 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o0 ?x) (not (block_grasp o0 ?x)))
          (when (block_grasp ?x o0) (not (block_grasp ?x o0)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o0-dir3
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o0 dir3)))
      (not (exists (?x - obj)(on ?x o0)))
      (not (exists (?x - obj)(on o0 ?x)))
      (not (ik_unfeasible_dir o0 dir3))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o0 ?x ?d) (not (block_push o0 ?x ?d)))
              (when (block_push ?x o0 ?d) (not (block_push ?x o0 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o0 ?x) (not (block_grasp o0 ?x)))
          (when (block_grasp ?x o0) (not (block_grasp ?x o0)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o0-dir4
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o0 dir4)))
      (not (exists (?x - obj)(on ?x o0)))
      (not (exists (?x - obj)(on o0 ?x)))
      (not (ik_unfeasible_dir o0 dir4))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o0 ?x ?d) (not (block_push o0 ?x ?d)))
              (when (block_push ?x o0 ?d) (not (block_push ?x o0 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o0 ?x) (not (block_grasp o0 ?x)))
          (when (block_grasp ?x o0) (not (block_grasp ?x o0)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o1-dir1
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o1 dir1)))
      (not (exists (?x - obj)(on ?x o1)))
      (not (exists (?x - obj)(on o1 ?x)))
      (not (ik_unfeasible_dir o1 dir1))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o1 ?x ?d) (not (block_push o1 ?x ?d)))
              (when (block_push ?x o1 ?d) (not (block_push ?x o1 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o1 ?x) (not (block_grasp o1 ?x)))
          (when (block_grasp ?x o1) (not (block_grasp ?x o1)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o1-dir2
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o1 dir2)))
      (not (exists (?x - obj)(on ?x o1)))
      (not (exists (?x - obj)(on o1 ?x)))
      (not (ik_unfeasible_dir o1 dir2))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o1 ?x ?d) (not (block_push o1 ?x ?d)))
              (when (block_push ?x o1 ?d) (not (block_push ?x o1 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o1 ?x) (not (block_grasp o1 ?x)))
          (when (block_grasp ?x o1) (not (block_grasp ?x o1)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o1-dir3
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o1 dir3)))
      (not (exists (?x - obj)(on ?x o1)))
      (not (exists (?x - obj)(on o1 ?x)))
      (not (ik_unfeasible_dir o1 dir3))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o1 ?x ?d) (not (block_push o1 ?x ?d)))
              (when (block_push ?x o1 ?d) (not (block_push ?x o1 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o1 ?x) (not (block_grasp o1 ?x)))
          (when (block_grasp ?x o1) (not (block_grasp ?x o1)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o1-dir4
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o1 dir4)))
      (not (exists (?x - obj)(on ?x o1)))
      (not (exists (?x - obj)(on o1 ?x)))
      (not (ik_unfeasible_dir o1 dir4))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o1 ?x ?d) (not (block_push o1 ?x ?d)))
              (when (block_push ?x o1 ?d) (not (block_push ?x o1 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o1 ?x) (not (block_grasp o1 ?x)))
          (when (block_grasp ?x o1) (not (block_grasp ?x o1)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o2-dir1
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o2 dir1)))
      (not (exists (?x - obj)(on ?x o2)))
      (not (exists (?x - obj)(on o2 ?x)))
      (not (ik_unfeasible_dir o2 dir1))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o2 ?x ?d) (not (block_push o2 ?x ?d)))
              (when (block_push ?x o2 ?d) (not (block_push ?x o2 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o2 ?x) (not (block_grasp o2 ?x)))
          (when (block_grasp ?x o2) (not (block_grasp ?x o2)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o2-dir2
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o2 dir2)))
      (not (exists (?x - obj)(on ?x o2)))
      (not (exists (?x - obj)(on o2 ?x)))
      (not (ik_unfeasible_dir o2 dir2))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o2 ?x ?d) (not (block_push o2 ?x ?d)))
              (when (block_push ?x o2 ?d) (not (block_push ?x o2 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o2 ?x) (not (block_grasp o2 ?x)))
          (when (block_grasp ?x o2) (not (block_grasp ?x o2)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o2-dir3
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o2 dir3)))
      (not (exists (?x - obj)(on ?x o2)))
      (not (exists (?x - obj)(on o2 ?x)))
      (not (ik_unfeasible_dir o2 dir3))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o2 ?x ?d) (not (block_push o2 ?x ?d)))
              (when (block_push ?x o2 ?d) (not (block_push ?x o2 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o2 ?x) (not (block_grasp o2 ?x)))
          (when (block_grasp ?x o2) (not (block_grasp ?x o2)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o2-dir4
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o2 dir4)))
      (not (exists (?x - obj)(on ?x o2)))
      (not (exists (?x - obj)(on o2 ?x)))
      (not (ik_unfeasible_dir o2 dir4))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o2 ?x ?d) (not (block_push o2 ?x ?d)))
              (when (block_push ?x o2 ?d) (not (block_push ?x o2 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o2 ?x) (not (block_grasp o2 ?x)))
          (when (block_grasp ?x o2) (not (block_grasp ?x o2)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o3-dir1
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o3 dir1)))
      (not (exists (?x - obj)(on ?x o3)))
      (not (exists (?x - obj)(on o3 ?x)))
      (not (ik_unfeasible_dir o3 dir1))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o3 ?x ?d) (not (block_push o3 ?x ?d)))
              (when (block_push ?x o3 ?d) (not (block_push ?x o3 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o3 ?x) (not (block_grasp o3 ?x)))
          (when (block_grasp ?x o3) (not (block_grasp ?x o3)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o3-dir2
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o3 dir2)))
      (not (exists (?x - obj)(on ?x o3)))
      (not (exists (?x - obj)(on o3 ?x)))
      (not (ik_unfeasible_dir o3 dir2))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o3 ?x ?d) (not (block_push o3 ?x ?d)))
              (when (block_push ?x o3 ?d) (not (block_push ?x o3 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o3 ?x) (not (block_grasp o3 ?x)))
          (when (block_grasp ?x o3) (not (block_grasp ?x o3)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o3-dir3
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o3 dir3)))
      (not (exists (?x - obj)(on ?x o3)))
      (not (exists (?x - obj)(on o3 ?x)))
      (not (ik_unfeasible_dir o3 dir3))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o3 ?x ?d) (not (block_push o3 ?x ?d)))
              (when (block_push ?x o3 ?d) (not (block_push ?x o3 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o3 ?x) (not (block_grasp o3 ?x)))
          (when (block_grasp ?x o3) (not (block_grasp ?x o3)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o3-dir4
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o3 dir4)))
      (not (exists (?x - obj)(on ?x o3)))
      (not (exists (?x - obj)(on o3 ?x)))
      (not (ik_unfeasible_dir o3 dir4))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o3 ?x ?d) (not (block_push o3 ?x ?d)))
              (when (block_push ?x o3 ?d) (not (block_push ?x o3 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o3 ?x) (not (block_grasp o3 ?x)))
          (when (block_grasp ?x o3) (not (block_grasp ?x o3)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o4-dir1
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o4 dir1)))
      (not (exists (?x - obj)(on ?x o4)))
      (not (exists (?x - obj)(on o4 ?x)))
      (not (ik_unfeasible_dir o4 dir1))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o4 ?x ?d) (not (block_push o4 ?x ?d)))
              (when (block_push ?x o4 ?d) (not (block_push ?x o4 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o4 ?x) (not (block_grasp o4 ?x)))
          (when (block_grasp ?x o4) (not (block_grasp ?x o4)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o4-dir2
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o4 dir2)))
      (not (exists (?x - obj)(on ?x o4)))
      (not (exists (?x - obj)(on o4 ?x)))
      (not (ik_unfeasible_dir o4 dir2))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o4 ?x ?d) (not (block_push o4 ?x ?d)))
              (when (block_push ?x o4 ?d) (not (block_push ?x o4 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o4 ?x) (not (block_grasp o4 ?x)))
          (when (block_grasp ?x o4) (not (block_grasp ?x o4)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o4-dir3
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o4 dir3)))
      (not (exists (?x - obj)(on ?x o4)))
      (not (exists (?x - obj)(on o4 ?x)))
      (not (ik_unfeasible_dir o4 dir3))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o4 ?x ?d) (not (block_push o4 ?x ?d)))
              (when (block_push ?x o4 ?d) (not (block_push ?x o4 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o4 ?x) (not (block_grasp o4 ?x)))
          (when (block_grasp ?x o4) (not (block_grasp ?x o4)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
  (:action push-o4-dir4
    :parameters ()
    :precondition
    (and
      (not (exists (?x - obj)(block_push ?x o4 dir4)))
      (not (exists (?x - obj)(on ?x o4)))
      (not (exists (?x - obj)(on o4 ?x)))
      (not (ik_unfeasible_dir o4 dir4))
    )
    :effect
    (and
      (forall (?x - obj)
        (and
          (forall (?d - direction)
            (and
              (when (block_push o4 ?x ?d) (not (block_push o4 ?x ?d)))
              (when (block_push ?x o4 ?d) (not (block_push ?x o4 ?d)))
              (when (ik_unfeasible_dir ?x ?d)(not (ik_unfeasible_dir ?x ?d)))
            )
          )
          (when (block_grasp o4 ?x) (not (block_grasp o4 ?x)))
          (when (block_grasp ?x o4) (not (block_grasp ?x o4)))
          (when (ik_unfeasible_grasp ?x)(not (ik_unfeasible_grasp ?x)))
        )
      )
      (increase (total-cost) 2)
    )
  )
)
