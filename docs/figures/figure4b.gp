set terminal svg size 997,620 dynamic noenhanced font 'sans,12'
set output 'figure4b.svg'
set linetype 1 lc rgb '#0072B2' dashtype 1
set linetype 2 lc rgb '#D55E00' dashtype 1
set linetype 3 lc rgb '#009E73' dashtype 1
set linetype 4 lc rgb '#CC79A7' dashtype 1
set linetype 5 lc rgb '#E69F00' dashtype 1
set title 'VPG-GD learning rates, step_mean scaling (matched)'
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key outside below maxcols 1
set grid
set logscale x
set xrange [20:*]
set xtics add ('0' 25)
set style fill transparent solid 0.2 noborder
plot 'figure4b.dat' index 0 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 1 notitle, 'figure4b.dat' index 0 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 1 title 'Table II, matched: VPG-GD with the optimal baseline, alpha = 0.02 ...', \
     'figure4b.dat' index 1 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 2 notitle, 'figure4b.dat' index 1 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 2 title 'Table II, matched: VPG-GD with the optimal baseline, alpha = 0.2 ...', \
     'figure4b.dat' index 2 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 3 notitle, 'figure4b.dat' index 2 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 3 title 'Table II, matched: VPG-GD with the optimal baseline, alpha = 2.0 ...', \
     'figure4b.dat' index 3 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 4 notitle, 'figure4b.dat' index 3 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 4 title 'Open question (Section IV-B): VPG-GD, alpha = 2.0, step_mean scaling, sigma learned', \
     'figure4b.dat' index 4 using ($1 > 0 ? $1 : 25):3:4 with filledcurves lt 5 notitle, 'figure4b.dat' index 4 using ($1 > 0 ? $1 : 25):2 with lines lw 2 lt 5 title 'VPG-GD, alpha = 2.0, step_mean scaling, leave-one-out optimal baseline'
