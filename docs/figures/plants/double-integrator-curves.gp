set terminal svg size 900,760 dynamic noenhanced font 'sans,12'
set output 'double-integrator-curves.svg'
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
set title 'Every method on the plant (cut at -20.14223061021736)'
set xlabel 'training episodes'
set yrange [-20.14223061021736:*]
set ylabel 'mean test cost'
set key outside below maxcols 1
set grid
set style fill transparent solid 0.2 noborder
plot 'double-integrator-curves.dat' index 0 using 1:3:4 with filledcurves lt 1 notitle, 'double-integrator-curves.dat' index 0 using 1:2 with lines lw 2 lt 1 title 'fd-rprop', \
     'double-integrator-curves.dat' index 1 using 1:3:4 with filledcurves lt 2 notitle, 'double-integrator-curves.dat' index 1 using 1:2 with lines lw 2 lt 2 title 'vpg-rprop', \
     'double-integrator-curves.dat' index 2 using 1:3:4 with filledcurves lt 3 notitle, 'double-integrator-curves.dat' index 2 using 1:2 with lines lw 2 lt 3 title 'enac-gd', \
     'double-integrator-curves.dat' index 3 using 1:3:4 with filledcurves lt 4 notitle, 'double-integrator-curves.dat' index 3 using 1:2 with lines lw 2 lt 4 title 'reinforce-gd', \
     'double-integrator-curves.dat' index 4 using 1:3:4 with filledcurves lt 5 notitle, 'double-integrator-curves.dat' index 4 using 1:2 with lines lw 2 lt 5 title 'vpg-adam', \
     'double-integrator-curves.dat' index 5 using 1:3:4 with filledcurves lt 6 notitle, 'double-integrator-curves.dat' index 5 using 1:2 with lines lw 2 lt 6 title 'vpg-fisher-step', \
     'double-integrator-curves.dat' index 6 using 1:3:4 with filledcurves lt 7 notitle, 'double-integrator-curves.dat' index 6 using 1:2 with lines lw 2 lt 7 title 'enac-fisher-step', \
     'double-integrator-curves.dat' index 7 using 1:3:4 with filledcurves lt 8 notitle, 'double-integrator-curves.dat' index 7 using 1:2 with lines lw 2 lt 8 title 'pgpe', \
     'double-integrator-curves.dat' index 8 using 1:3:4 with filledcurves lt 9 notitle, 'double-integrator-curves.dat' index 8 using 1:2 with lines lw 2 lt 9 title 'ars-v1', \
     'double-integrator-curves.dat' index 9 using 1:3:4 with filledcurves lt 10 notitle, 'double-integrator-curves.dat' index 9 using 1:2 with lines lw 2 lt 10 title 'ars-v2t', \
     'double-integrator-curves.dat' index 10 using 1:3:4 with filledcurves lt 11 notitle, 'double-integrator-curves.dat' index 10 using 1:2 with lines lw 2 lt 11 title 'cmaes', \
     'double-integrator-curves.dat' index 11 using 1:3:4 with filledcurves lt 12 notitle, 'double-integrator-curves.dat' index 11 using 1:2 with lines lw 2 lt 12 title 'cmaes-uh'
