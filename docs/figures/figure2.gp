set terminal svg size 900,420 dynamic noenhanced font 'sans,12'
set output 'figure2.svg'
set linetype 1 lc rgb '#0072B2' dashtype 1
set linetype 2 lc rgb '#D55E00' dashtype 1
set title 'Cart position from (0, 0, 0.5 m, 0)'
set xlabel 'time steps (0.02 s)'
set ylabel 'position [m]'
set grid
plot 'figure2.dat' using 1:2 with lines lw 2 lt 1 title 'initial (test cost -384.4)', '' using 1:3 with lines lw 2 lt 2 title 'after 1,500 episodes of VPG-Rprop (test cost -125.1)'
