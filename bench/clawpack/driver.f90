! Driver around Clawpack classic's claw2 for scripts/against_clawpack.sh (thinfsi,
! docs/performance.md "Against Clawpack"). Our own code; the Clawpack sources are in src/.
!
!   claw_bench bench N STEPS   four-quadrant 2D Riemann problem of bench_fluid on N^2 cells of
!                              [0,1]^2, extrapolation on every side; 5 untimed steps, then STEPS
!                              timed single-step claw2 calls (next dt carried from the last, as
!                              claw2ez does)
!   claw_bench vortex N        isentropic vortex of bench/fluid/accuracy.cpp on N^2 cells of
!                              periodic [-5,5]^2, one claw2 call from t = 0 to 10; L1 error of
!                              density at cell centres against the initial (= exact) state, * h^2
!
! Settings (Clawpack 5 ClawInputData defaults, MC limiter): variable dt, cfl_desired 0.9,
! cfl_max 1.0, order 2, transverse_waves 2, mthlim 4 on all 4 waves, 2 ghost cells,
! dt_initial 1e-5, dt_max 1e99, no f-waves, no capacity, no aux, no source.

! ---- user routines claw2 names ----
subroutine b4step2(mbc,mx,my,meqn,q,xlower,ylower,dx,dy,t,dt,maux,aux)
  implicit none
  integer, intent(in) :: mbc, mx, my, meqn, maux
  double precision, intent(in) :: xlower, ylower, dx, dy, t, dt
  double precision :: q(meqn,1-mbc:mx+mbc,1-mbc:my+mbc)
  double precision :: aux(maux,1-mbc:mx+mbc,1-mbc:my+mbc)
end subroutine b4step2

subroutine src2(meqn,mbc,mx,my,xlower,ylower,dx,dy,q,maux,aux,t,dt)
  implicit none
  integer, intent(in) :: meqn, mbc, mx, my, maux
  double precision, intent(in) :: xlower, ylower, dx, dy, t, dt
  double precision :: q(meqn,1-mbc:mx+mbc,1-mbc:my+mbc)
  double precision :: aux(maux,1-mbc:mx+mbc,1-mbc:my+mbc)
end subroutine src2

subroutine dimsp2()
  implicit none
  write(0,*) 'claw_bench: dimsp2 (dimensional splitting) is not part of this build'
  stop 1
end subroutine dimsp2

module claw_bench_setup
  implicit none
  double precision, parameter :: g = 1.4d0
contains
  ! conserved state from primitive
  subroutine cons(rho, u, v, p, q)
    double precision, intent(in) :: rho, u, v, p
    double precision, intent(out) :: q(4)
    q(1) = rho
    q(2) = rho * u
    q(3) = rho * v
    q(4) = p / (g - 1.d0) + 0.5d0 * rho * (u * u + v * v)
  end subroutine cons

  ! bench/fluid/roofline.hpp quadrants(): Lax-Liu configuration 3 split at 0.5
  subroutine quadrants(x, y, rho, u, v, p)
    double precision, intent(in) :: x, y
    double precision, intent(out) :: rho, u, v, p
    if (x > 0.5d0 .and. y > 0.5d0) then
      rho = 1.5d0; u = 0.d0; v = 0.d0; p = 1.5d0
    else if (x <= 0.5d0 .and. y > 0.5d0) then
      rho = 0.5323d0; u = 1.206d0; v = 0.d0; p = 0.3d0
    else if (x <= 0.5d0 .and. y <= 0.5d0) then
      rho = 0.138d0; u = 1.206d0; v = 1.206d0; p = 0.029d0
    else
      rho = 0.5323d0; u = 0.d0; v = 1.206d0; p = 0.3d0
    end if
  end subroutine quadrants

  ! bench/fluid/accuracy.cpp vortex(): beta 5, free stream (1, 1)
  subroutine vortex(x, y, rho, u, v, p)
    double precision, intent(in) :: x, y
    double precision, intent(out) :: rho, u, v, p
    double precision, parameter :: beta = 5.d0, pi = 3.14159265358979323846d0
    double precision :: r2, du, t
    r2 = x * x + y * y
    du = beta / (2.d0 * pi) * exp(0.5d0 * (1.d0 - r2))
    t = 1.d0 - (g - 1.d0) * beta * beta / (8.d0 * g * pi * pi) * exp(1.d0 - r2)
    rho = t ** (1.d0 / (g - 1.d0))
    u = 1.d0 - du * y
    v = 1.d0 + du * x
    p = rho * t
  end subroutine vortex

  function num(x) result(s)
    double precision, intent(in) :: x
    character(len=:), allocatable :: s
    character(len=32) :: b
    write(b, '(es17.10)') x
    s = trim(adjustl(b))
  end function num

  function int_str(i) result(s)
    integer, intent(in) :: i
    character(len=:), allocatable :: s
    character(len=24) :: b
    write(b, '(i0)') i
    s = trim(b)
  end function int_str
end module claw_bench_setup

program claw_bench
  use claw_bench_setup
  implicit none
  external :: bc2, rpn2, rpt2, src2, b4step2
  integer, parameter :: meqn = 4, mwaves = 4, mbc = 2
  integer :: maux, mx, my, nsteps, i, j, k, info, mwork, maxm
  integer :: method(7), mthlim(mwaves), mthbc(4), nv(2)
  double precision :: dtv(5), cflv(4), xlower, ylower, dx, dy, t, tend
  double precision :: x, y, rho, u, v, p, c0, c1, sim_time, courant_sum, l1
  double precision, allocatable :: q(:,:,:), aux(:,:,:), work(:)
  logical :: use_fwaves
  character(len=64) :: mode, arg
  double precision :: gamma
  common /cparam/ gamma

  gamma = g
  if (command_argument_count() < 2) call usage()
  call get_command_argument(1, mode)
  call get_command_argument(2, arg)
  read(arg, *, iostat=info) mx
  if (info /= 0 .or. mx < 1) call usage()
  my = mx
  maxm = max(mx, my)
  maux = 0
  use_fwaves = .false.

  method(1) = 1      ! variable dt
  method(2) = 2      ! order 2
  method(3) = 2      ! transverse waves 2
  method(4) = 0      ! quiet
  method(5) = 0      ! no source
  method(6) = 0      ! no capacity
  method(7) = maux
  mthlim = 4         ! MC on all waves
  cflv(1) = 1.0d0    ! cfl_max
  cflv(2) = 0.9d0    ! cfl_desired
  cflv(3:4) = 0.d0
  dtv(1) = 1.d-5     ! dt_initial
  dtv(2) = 1.d99     ! dt_max
  dtv(3:5) = 0.d0
  nv(1) = 500000     ! steps_max (far above what either problem needs)
  nv(2) = 0

  mwork = (maxm + 2*mbc) * (10*meqn + mwaves + meqn*mwaves + 3*maux + 2) &
          + (mx + 2*mbc) * (my + 2*mbc) * meqn
  allocate(q(meqn, 1-mbc:mx+mbc, 1-mbc:my+mbc), aux(1, 1, 1), work(mwork))
  q = 0.d0
  work = 0.d0

  select case (trim(mode))
  case ('bench')
    if (command_argument_count() /= 3) call usage()
    call get_command_argument(3, arg)
    read(arg, *, iostat=info) nsteps
    if (info /= 0 .or. nsteps < 1) call usage()
    xlower = 0.d0; ylower = 0.d0
    dx = 1.d0 / mx; dy = 1.d0 / my
    mthbc = 1          ! extrapolation on every side
    call fill(quadrants)
    t = 0.d0
    do k = 1, 5
      call one_step()
    end do
    sim_time = 0.d0
    courant_sum = 0.d0
    call cpu_time(c0)
    do k = 1, nsteps
      call one_step()
    end do
    call cpu_time(c1)
    write(*, '(a)') 'n' // char(9) // 'steps' // char(9) // 'cpu_s' // char(9) // &
      'cell_updates_per_s' // char(9) // 'sim_time_per_s' // char(9) // 'mean_courant' // &
      char(9) // 'sim_time' // char(9) // 't' // char(9) // 'next_dt'
    write(*, '(a)') int_str(mx) // char(9) // int_str(nsteps) // char(9) // num(c1 - c0) // &
      char(9) // num(dble(mx) * dble(my) * nsteps / (c1 - c0)) // char(9) // &
      num(sim_time / (c1 - c0)) // char(9) // num(courant_sum / nsteps) // char(9) // &
      num(sim_time) // char(9) // num(t) // char(9) // num(dtv(1))
  case ('vortex')
    if (command_argument_count() /= 2) call usage()
    xlower = -5.d0; ylower = -5.d0
    dx = 10.d0 / mx; dy = 10.d0 / my
    mthbc = 2          ! periodic
    call fill(vortex)
    t = 0.d0
    tend = 10.d0
    call cpu_time(c0)
    call claw2(meqn, mwaves, maux, mbc, mx, my, q, aux, xlower, ylower, dx, dy, t, tend, &
               dtv, cflv, nv, method, mthlim, mthbc, work, mwork, use_fwaves, info, &
               bc2, rpn2, rpt2, src2, b4step2)
    call cpu_time(c1)
    if (info /= 0) then
      write(0, *) 'claw_bench: claw2 returned info =', info
      stop 1
    end if
    l1 = 0.d0
    do j = 1, my
      do i = 1, mx
        x = xlower + (i - 0.5d0) * dx
        y = ylower + (j - 0.5d0) * dy
        call vortex(x, y, rho, u, v, p)
        l1 = l1 + abs(q(1, i, j) - rho)
      end do
    end do
    l1 = l1 * dx * dy
    write(*, '(a)') 'n' // char(9) // 'steps' // char(9) // 'cpu_s' // char(9) // 'l1_rho' // &
      char(9) // 't' // char(9) // 'max_courant'
    write(*, '(a)') int_str(mx) // char(9) // int_str(nv(2)) // char(9) // num(c1 - c0) // &
      char(9) // num(l1) // char(9) // num(tend) // char(9) // num(cflv(3))
  case default
    call usage()
  end select
  ! (no STOP here: gfortran's STOP prints a note on signalling IEEE flags, e.g. denormals)

contains

  ! q at the cell centres from init(x, y, rho, u, v, p)
  subroutine fill(init)
    interface
      subroutine init(x, y, rho, u, v, p)
        double precision, intent(in) :: x, y
        double precision, intent(out) :: rho, u, v, p
      end subroutine init
    end interface
    do j = 1, my
      do i = 1, mx
        x = xlower + (i - 0.5d0) * dx
        y = ylower + (j - 0.5d0) * dy
        call init(x, y, rho, u, v, p)
        call cons(rho, u, v, p, q(:, i, j))
      end do
    end do
  end subroutine fill

  ! one claw2 call in single-step mode (tend < tstart); the next dt carried from the last
  subroutine one_step()
    double precision :: t0, te
    t0 = t
    te = t0 - 1.d0
    call claw2(meqn, mwaves, maux, mbc, mx, my, q, aux, xlower, ylower, dx, dy, t0, te, &
               dtv, cflv, nv, method, mthlim, mthbc, work, mwork, use_fwaves, info, &
               bc2, rpn2, rpt2, src2, b4step2)
    if (info /= 0) then
      write(0, *) 'claw_bench: claw2 returned info =', info
      stop 1
    end if
    sim_time = sim_time + (te - t)
    courant_sum = courant_sum + cflv(4)
    t = te
    dtv(1) = dtv(5)
  end subroutine one_step

  subroutine usage()
    write(0, '(a)') 'usage: claw_bench bench N STEPS | claw_bench vortex N'
    stop 2
  end subroutine usage
end program claw_bench
