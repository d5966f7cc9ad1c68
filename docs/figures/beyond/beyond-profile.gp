set terminal svg size 900,520 dynamic noenhanced font 'sans,12'
set output 'beyond-profile.svg'
set linetype 1 lc rgb '#0072B2' dashtype 1
set linetype 2 lc rgb '#D55E00' dashtype 1
set linetype 3 lc rgb '#009E73' dashtype 1
set linetype 4 lc rgb '#CC79A7' dashtype 1
set linetype 5 lc rgb '#E69F00' dashtype 1
set linetype 6 lc rgb '#56B4E9' dashtype 1
set linetype 7 lc rgb '#000000' dashtype 1
set linetype 8 lc rgb '#999999' dashtype 1
set linetype 9 lc rgb '#0072B2' dashtype 2
set linetype 10 lc rgb '#D55E00' dashtype 2
set linetype 11 lc rgb '#009E73' dashtype 2
set linetype 12 lc rgb '#CC79A7' dashtype 2
set linetype 13 lc rgb '#E69F00' dashtype 2
set linetype 14 lc rgb '#56B4E9' dashtype 2
set linetype 15 lc rgb '#000000' dashtype 2
set linetype 16 lc rgb '#999999' dashtype 2
set linetype 17 lc rgb '#0072B2' dashtype 3
set linetype 18 lc rgb '#D55E00' dashtype 3
set linetype 19 lc rgb '#009E73' dashtype 3
set title 'Performance profile of the final score'
set xlabel 'tau (score normalised by the optimum, (R - R0)/(R* - R0))'
set ylabel 'fraction of repeats above tau'
set key outside right
set grid
plot 'beyond-profile.dat' index 0 using 1:2 with lines lw 2 lt 1 title 'fd-rprop', \
     'beyond-profile.dat' index 1 using 1:2 with lines lw 2 lt 2 title 'vpg-rprop', \
     'beyond-profile.dat' index 2 using 1:2 with lines lw 2 lt 3 title 'enac-gd', \
     'beyond-profile.dat' index 3 using 1:2 with lines lw 2 lt 4 title 'reinforce-rprop', \
     'beyond-profile.dat' index 4 using 1:2 with lines lw 2 lt 5 title 'reinforce-gd', \
     'beyond-profile.dat' index 5 using 1:2 with lines lw 2 lt 6 title 'vpg-adam', \
     'beyond-profile.dat' index 6 using 1:2 with lines lw 2 lt 7 title 'vpg-fisher-step', \
     'beyond-profile.dat' index 7 using 1:2 with lines lw 2 lt 8 title 'enac-fisher-step', \
     'beyond-profile.dat' index 8 using 1:2 with lines lw 2 lt 9 title 'pgpe', \
     'beyond-profile.dat' index 9 using 1:2 with lines lw 2 lt 10 title 'ars-v1', \
     'beyond-profile.dat' index 10 using 1:2 with lines lw 2 lt 11 title 'ars-v1t', \
     'beyond-profile.dat' index 11 using 1:2 with lines lw 2 lt 12 title 'ars-v2', \
     'beyond-profile.dat' index 12 using 1:2 with lines lw 2 lt 13 title 'ars-v2-hold', \
     'beyond-profile.dat' index 13 using 1:2 with lines lw 2 lt 14 title 'ars-v2t', \
     'beyond-profile.dat' index 14 using 1:2 with lines lw 2 lt 15 title 'ars-v2t-hold', \
     'beyond-profile.dat' index 15 using 1:2 with lines lw 2 lt 16 title 'cmaes', \
     'beyond-profile.dat' index 16 using 1:2 with lines lw 2 lt 17 title 'cmaes-crn', \
     'beyond-profile.dat' index 17 using 1:2 with lines lw 2 lt 18 title 'cmaes-uh', \
     'beyond-profile.dat' index 18 using 1:2 with lines lw 2 lt 19 title 'snes'
